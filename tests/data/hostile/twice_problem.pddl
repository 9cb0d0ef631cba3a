(define (problem twice-1) (:domain twice) (:objects a) (:init (free)) (:goal (h a)))
