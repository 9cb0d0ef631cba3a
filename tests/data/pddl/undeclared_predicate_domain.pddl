(define (domain d)
  (:predicates (p ?x))
  (:action a :parameters (?x) :effect (and (p ?x) (q ?x))))
