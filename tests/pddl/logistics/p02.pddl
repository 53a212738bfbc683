; One package to another city: truck, plane, truck.
(define (problem two-cities)
  (:domain small-logistics)
  (:objects t1 t2 - truck  plane - airplane  c1 c2 - city
            home1 home2 - location  port1 port2 - airport  pkg - package)
  (:init (in-city home1 c1) (in-city port1 c1)
         (in-city home2 c2) (in-city port2 c2)
         (at t1 home1) (at t2 port2) (at plane port1) (at pkg home1))
  (:goal (at pkg home2)))
