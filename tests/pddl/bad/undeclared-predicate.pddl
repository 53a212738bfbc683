(define (domain typo)
  (:requirements :strips)
  (:predicates (on ?x ?y) (clear ?x))
  (:action move
    :parameters (?x ?y)
    :precondition (and (clear ?x) (clr ?y))
    :effect (on ?x ?y)))
