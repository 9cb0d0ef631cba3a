;; Unsolvable already in the delete relaxation: no action adds (r) without (p).
(define (problem switch_unreachable) (:domain switch) (:init (q)) (:goal (r)))
