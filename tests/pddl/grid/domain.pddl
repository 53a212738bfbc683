; Grid navigation like the soccer field, written for cpop's tests: robots
; move between neighbouring cells that no robot occupies, grab a ball in
; their cell and kick it to a neighbouring cell.  Uses
; :negative-preconditions (a free cell) and :equality.
(define (domain soccer-grid)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types cell robot ball)
  (:predicates (at ?r - robot ?c - cell)
               (ball-at ?b - ball ?c - cell)
               (adjacent ?from - cell ?to - cell)
               (occupied ?c - cell)
               (has ?r - robot ?b - ball)
               (hands-free ?r - robot))
  (:action move
    :parameters (?r - robot ?from - cell ?to - cell)
    :precondition (and (at ?r ?from) (adjacent ?from ?to)
                       (not (occupied ?to)))
    :effect (and (at ?r ?to) (occupied ?to)
                 (not (at ?r ?from)) (not (occupied ?from))))
  (:action grab
    :parameters (?r - robot ?b - ball ?c - cell)
    :precondition (and (at ?r ?c) (ball-at ?b ?c) (hands-free ?r))
    :effect (and (has ?r ?b) (not (ball-at ?b ?c)) (not (hands-free ?r))))
  (:action kick
    :parameters (?r - robot ?b - ball ?from - cell ?to - cell)
    :precondition (and (has ?r ?b) (at ?r ?from) (adjacent ?from ?to)
                       (not (= ?from ?to)))
    :effect (and (ball-at ?b ?to) (hands-free ?r) (not (has ?r ?b)))))
