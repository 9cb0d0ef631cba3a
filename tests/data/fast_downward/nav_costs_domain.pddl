;; The same domain as nav_alfred_domain.pddl, written by hand in the :action-costs form.
(define (domain nav_costs)
 (:requirements :adl :action-costs)
 (:types agent location object)
 (:predicates
    (atLocation ?a - agent ?l - location)
    (objectAtLocation ?o - object ?l - location)
    (holds ?a - agent ?o - object)
    (holdsAny ?a - agent))
 (:functions
    (distance ?from ?to - location) - number
    (total-cost) - number)
 (:action GotoLocation
    :parameters (?a - agent ?lStart - location ?lEnd - location)
    :precondition (atLocation ?a ?lStart)
    :effect (and (atLocation ?a ?lEnd)
                 (not (atLocation ?a ?lStart))
                 (increase (total-cost) (distance ?lStart ?lEnd))))
 (:action PickupObject
    :parameters (?a - agent ?l - location ?o - object)
    :precondition (and (atLocation ?a ?l) (objectAtLocation ?o ?l) (not (holdsAny ?a)))
    :effect (and (holds ?a ?o)
                 (holdsAny ?a)
                 (not (objectAtLocation ?o ?l))
                 (increase (total-cost) 1))))
