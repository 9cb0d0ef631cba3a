;; From (p), either (q) or (r) can be made true, never both.
(define (domain switch)
 (:requirements :strips)
 (:predicates (p) (q) (r))
 (:action make-q :precondition (p) :effect (and (q) (not (p))))
 (:action make-r :precondition (p) :effect (and (r) (not (p)))))
