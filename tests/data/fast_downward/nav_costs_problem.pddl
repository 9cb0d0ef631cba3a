;; nav_alfred_problem.pddl in the :action-costs form, written by hand.
(define (problem nav_costs_1)
 (:domain nav_costs)
 (:objects
    agent1 - agent
    Apple - object
    l1 l2 l3 l4 - location)
 (:init
    (= (total-cost) 0)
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
 (:goal (and (atLocation agent1 l4) (holds agent1 Apple)))
 (:metric minimize (total-cost)))
