;; The action `pickup` declared twice: the second definition must not be read.
(define (domain twice) (:predicates (h ?x) (free))
 (:action pickup :parameters (?x) :precondition (free) :effect (and (h ?x) (not (free))))
 (:action pickup :parameters (?x) :precondition (h ?x) :effect (free)))
