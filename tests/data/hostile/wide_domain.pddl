;; One action with 30 parameters of one type: 50^30 instances over the problem's objects.
(define (domain wide) (:requirements :typing) (:types obj)
 (:predicates (done) (p ?x - obj))
 (:action big :parameters (?x0 - obj ?x1 - obj ?x2 - obj ?x3 - obj ?x4 - obj ?x5 - obj ?x6 - obj ?x7 - obj ?x8 - obj ?x9 - obj ?x10 - obj ?x11 - obj ?x12 - obj ?x13 - obj ?x14 - obj ?x15 - obj ?x16 - obj ?x17 - obj ?x18 - obj ?x19 - obj ?x20 - obj ?x21 - obj ?x22 - obj ?x23 - obj ?x24 - obj ?x25 - obj ?x26 - obj ?x27 - obj ?x28 - obj ?x29 - obj) :precondition (and) :effect (done)))
