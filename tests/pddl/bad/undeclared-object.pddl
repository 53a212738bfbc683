; A problem for tests/pddl/blocks/domain.pddl naming an object it never declares.
(define (problem ghost)
  (:domain hand-blocks)
  (:objects a b - block)
  (:init (ontable a) (ontable b) (clear a) (clear b) (handempty))
  (:goal (and (on a c))))
