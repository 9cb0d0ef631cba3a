;; A small navigation-and-pickup domain written the way ALFRED writes costs:
;; `totalCost`, a `distance` function with untyped parameters, no :action-costs.
(define (domain nav_alfred)
 (:requirements :adl)
 (:types agent location object)
 (:predicates
    (atLocation ?a - agent ?l - location)
    (objectAtLocation ?o - object ?l - location)
    (holds ?a - agent ?o - object)
    (holdsAny ?a - agent))
 (:functions
    (distance ?from ?to)
    (totalCost))
 (:action GotoLocation
    :parameters (?a - agent ?lStart - location ?lEnd - location)
    :precondition (atLocation ?a ?lStart)
    :effect (and (atLocation ?a ?lEnd)
                 (not (atLocation ?a ?lStart))
                 (increase (totalCost) (distance ?lStart ?lEnd))))
 (:action PickupObject
    :parameters (?a - agent ?l - location ?o - object)
    :precondition (and (atLocation ?a ?l) (objectAtLocation ?o ?l) (not (holdsAny ?a)))
    :effect (and (holds ?a ?o)
                 (holdsAny ?a)
                 (not (objectAtLocation ?o ?l))
                 (increase (totalCost) 1))))
