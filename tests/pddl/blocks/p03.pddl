; Two towers swapped onto each other.
(define (problem two-towers)
  (:domain hand-blocks)
  (:objects a b c d - block)
  (:init (ontable a) (on b a) (ontable c) (on d c) (clear b) (clear d)
         (handempty))
  (:goal (and (on a d) (on c b))))
