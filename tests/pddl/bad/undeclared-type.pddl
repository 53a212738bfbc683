(define (domain bad-type)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - blok)))
