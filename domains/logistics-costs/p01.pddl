; One package from a town of city c1 to a town of city c2.
(define (problem logistics-costs-1)
  (:domain logistics-costs)
  (:objects c1 c2 - city
            a1 a2 - airport
            l1 l2 - location
            t1 t2 - truck
            plane - airplane
            pk - package)
  (:init (in-city a1 c1) (in-city l1 c1) (in-city a2 c2) (in-city l2 c2)
         (at t1 l1) (at t2 a2) (at plane a1) (at pk l1)
         (= (road-length l1 a1) 3) (= (road-length a1 l1) 3)
         (= (road-length l2 a2) 4) (= (road-length a2 l2) 4)
         (= (road-length a1 a2) 20) (= (road-length a2 a1) 20)
         (= (total-cost) 0))
  (:goal (at pk l2))
  (:metric minimize (total-cost)))
