;; Two costs of 1e19: each fits in u64, their sum does not.
(define (problem roads-wrap) (:domain roads) (:objects s m g - place)
 (:init (at s) (road s m) (road m g) (= (len s m) 10000000000000000000) (= (len m g) 10000000000000000000) (= (total-cost) 0))
 (:goal (at g)) (:metric minimize (total-cost)))
