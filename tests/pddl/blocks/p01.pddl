; The Sussman anomaly: c on a, b on the table; goal a on b on c.
(define (problem sussman)
  (:domain hand-blocks)
  (:objects a b c - block)
  (:init (on c a) (ontable a) (ontable b) (clear c) (clear b) (handempty))
  (:goal (and (on a b) (on b c))))
