;; The shortest plan (3 steps, cost 8) is not the cheapest (4 steps, cost 7):
;; l1 -> l2 -> l3, pick up the apple, l3 -> l4. The metric comes before the objects and
;; one location is declared twice, as in ALFRED's generated problems.
(define (problem nav_alfred_1)
 (:domain nav_alfred)
 (:metric minimize (totalCost))
 (:objects
    agent1 - agent
    Apple - object
    l1 - location
    l2 - location
    l3 - location
    l4 - location
    l3 - location)
 (:init
    (= (totalCost) 0)
    (atLocation agent1 l1)
    (objectAtLocation Apple l3)
    (= (distance l1 l2) 2) (= (distance l2 l1) 2)
    (= (distance l1 l3) 5) (= (distance l3 l1) 5)
    (= (distance l1 l4) 10) (= (distance l4 l1) 10)
    (= (distance l2 l3) 2) (= (distance l3 l2) 2)
    (= (distance l2 l4) 9) (= (distance l4 l2) 9)
    (= (distance l3 l4) 2) (= (distance l4 l3) 2)
    (= (distance l1 l1) 0) (= (distance l2 l2) 0)
    (= (distance l3 l3) 0) (= (distance l4 l4) 0))
 (:goal (and (atLocation agent1 l4) (holds agent1 Apple))))
