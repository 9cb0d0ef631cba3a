;; Roads with lengths: the cost of a drive is the length of its road.
(define (domain roads) (:requirements :typing :action-costs) (:types place)
 (:predicates (at ?p - place) (road ?a ?b - place))
 (:functions (total-cost) - number (len ?a ?b - place) - number)
 (:action drive :parameters (?a ?b - place) :precondition (and (at ?a) (road ?a ?b))
   :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (len ?a ?b)))))
