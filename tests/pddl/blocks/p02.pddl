; Four blocks: reverse a tower d-c-b-a (a on top) into a-b-c-d (d on top).
(define (problem reverse-4)
  (:domain hand-blocks)
  (:objects a b c d - block)
  (:init (ontable d) (on c d) (on b c) (on a b) (clear a) (handempty))
  (:goal (and (on b a) (on c b) (on d c))))
