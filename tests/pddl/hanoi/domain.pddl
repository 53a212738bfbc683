; Towers of Hanoi, untyped: discs and pegs are both "places" a disc can
; sit on; (smaller ?x ?y) says disc ?x may sit on ?y.  Written for cpop.
(define (domain hanoi)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y) (smaller ?x ?y) (disc ?x))
  (:action move
    :parameters (?disc ?from ?to)
    :precondition (and (disc ?disc) (smaller ?disc ?to) (on ?disc ?from)
                       (clear ?disc) (clear ?to))
    :effect (and (clear ?from) (on ?disc ?to)
                 (not (on ?disc ?from)) (not (clear ?to)))))
