(define (domain with-axioms)
  (:requirements :strips)
  (:predicates (p ?x) (q ?x))
  (:derived (q ?x) (p ?x)))
