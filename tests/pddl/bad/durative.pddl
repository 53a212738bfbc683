(define (domain temporal)
  (:requirements :strips :durative-actions)
  (:predicates (p)))
