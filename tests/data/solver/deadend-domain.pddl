; Two roads from the start: the cheap one leads to a dead end, the other to the goal.
; Reachable-state search must prove the task unsolvable after the bridge burns.
(define (domain bridges)
  (:requirements :strips :negative-preconditions :action-costs)
  (:predicates (at ?p) (road ?a ?b) (burnt))
  (:functions (total-cost) - number)
  (:action walk
    :parameters (?a ?b)
    :precondition (and (at ?a) (road ?a ?b) (not (burnt)))
    :effect (and (not (at ?a)) (at ?b) (burnt) (increase (total-cost) 1))))
