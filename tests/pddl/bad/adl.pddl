; Declares a requirement cpop does not read.
(define (domain needs-adl)
  (:requirements :strips :adl)
  (:predicates (p ?x))
  (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))
