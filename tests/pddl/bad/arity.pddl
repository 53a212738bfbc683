(define (domain wrong-arity)
  (:requirements :strips)
  (:predicates (on ?x ?y) (clear ?x))
  (:action move
    :parameters (?x ?y)
    :precondition (and (clear ?x) (clear ?y))
    :effect (on ?x)))
