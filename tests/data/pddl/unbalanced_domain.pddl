(define (domain broken)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (and (p ?x)
    :effect (p ?x)))
