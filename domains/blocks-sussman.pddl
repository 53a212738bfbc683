; The Sussman anomaly in the one-action blocks world: c is on a, a and b
; on the table; the goal is the tower a on b on c.
(define (problem sussman)
  (:domain blocks)
  (:objects a b c - block)
  (:init (on c a) (on a table) (on b table)
         (clear c) (clear b) (clear table))
  (:goal (and (on a b) (on b c))))
