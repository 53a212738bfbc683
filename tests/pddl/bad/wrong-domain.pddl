; A problem for some other domain.
(define (problem elsewhere)
  (:domain logistics)
  (:objects a - block)
  (:init (ontable a))
  (:goal (clear a)))
