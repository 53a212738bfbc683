(define (domain made-up)
  (:requirements :strips :teleportation)
  (:predicates (p)))
