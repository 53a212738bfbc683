(define (domain numeric)
  (:requirements :strips)
  (:predicates (p ?x))
  (:functions (fuel ?x)))
