; The continuous-planning scenario of Russell & Norvig (AIMA, 2nd ed.,
; section 12.6) in the one-action blocks world: the goal is c on d on b.
; Here d starts under e, so the agent's first move clears d; the test
; environment (tests/test_agent_protocol.py) then lets another agent put d
; on b, makes the agent's move of c fail (c lands on a) and checks that the
; agent still reaches the goal without redoing the move of d.
(define (problem rn-continuous)
  (:domain blocks)
  (:objects a b c d e f g - block)
  (:init (on a table) (on b table) (on f table) (on g table)
         (on c f) (on d g) (on e d)
         (clear a) (clear b) (clear c) (clear e) (clear table))
  (:goal (and (on c d) (on d b))))
