; One package across town by truck.
(define (problem across-town)
  (:domain small-logistics)
  (:objects t1 - truck  c1 - city  home - location  port1 - airport
            pkg - package)
  (:init (in-city home c1) (in-city port1 c1)
         (at t1 port1) (at pkg home))
  (:goal (at pkg port1)))
