(define (problem nested-3) (:domain nested) (:objects a b c - obj) (:init (p a)) (:goal (done)))
