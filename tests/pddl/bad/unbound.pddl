(define (domain unbound-effect)
  (:requirements :strips)
  (:predicates (on ?x ?y) (clear ?x))
  (:action move
    :parameters (?x ?y)
    :precondition (and (clear ?x) (clear ?y))
    :effect (and (on ?x ?y) (not (clear ?z)))))
