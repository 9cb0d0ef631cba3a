;; s->m1->m2->g of 0.4 each (1.2) against s->g of 1.
(define (problem roads-fraction) (:domain roads) (:objects s m1 m2 g - place)
 (:init (at s) (road s m1) (road m1 m2) (road m2 g) (road s g) (= (len s m1) 0.4) (= (len m1 m2) 0.4) (= (len m2 g) 0.4) (= (len s g) 1) (= (total-cost) 0))
 (:goal (at g)) (:metric minimize (total-cost)))
