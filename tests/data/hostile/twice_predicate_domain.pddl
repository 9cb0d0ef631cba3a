;; The predicate `h` declared twice, with two arities.
(define (domain twice) (:predicates (h ?x) (free) (h ?x ?y))
 (:action pickup :parameters (?x) :precondition (free) :effect (and (h ?x) (not (free)))))
