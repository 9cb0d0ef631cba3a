;; Unsolvable, though its delete relaxation is solvable: the search must prove it.
(define (problem switch_both) (:domain switch) (:init (p)) (:goal (and (q) (r))))
