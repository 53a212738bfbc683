; The blocks world of Russell & Norvig (AIMA, 2nd ed., section 12.6, the
; continuous-planning example) written for cpop: one action, move, that
; takes a block from a block or the table onto a block or the table.
;
; The table is always clear.  PDDL applies an action's deletes before its
; adds, so `move` re-adds (clear table) after deleting (clear ?to): when
; ?to is the table it stays clear, and any other move leaves it so.  A
; problem lists (clear table) in its :init.
(define (domain blocks)
  (:requirements :strips :typing :equality)
  (:types block - place)
  (:constants table - place)
  (:predicates (on ?b - block ?x - place)
               (clear ?x - place))
  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to)
                       (not (= ?b ?to)) (not (= ?from ?to)))
    :effect (and (on ?b ?to) (clear ?from) (clear table)
                 (not (on ?b ?from)) (not (clear ?to)))))
