;; Five parameters over 40 objects, each bound by a precondition atom: 40^5 instances.
(define (domain five) (:requirements :typing) (:types obj)
 (:predicates (done) (p ?x - obj) (q ?x - obj))
 (:action big :parameters (?x0 - obj ?x1 - obj ?x2 - obj ?x3 - obj ?x4 - obj) :precondition (and (p ?x0) (p ?x1) (p ?x2) (p ?x3) (p ?x4)) :effect (and (q ?x0) (not (p ?x1)))))
