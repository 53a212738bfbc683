(define (domain either-types)
  (:requirements :strips :typing)
  (:types a b)
  (:predicates (p ?x - (either a b))))
