; A rover that may drive only with fuel left: a numeric precondition, which roblm
; reads but does not plan with.
(define (domain fuelled-rover)
  (:requirements :strips :numeric-fluents)
  (:predicates (at ?p) (road ?a ?b))
  (:functions (fuel))
  (:action drive
    :parameters (?a ?b)
    :precondition (and (at ?a) (road ?a ?b) (>= (fuel) 1))
    :effect (and (not (at ?a)) (at ?b) (decrease (fuel) 1))))
