;; Whole costs: s->m->g (2 + 3) against s->g (7).
(define (problem roads-ok) (:domain roads) (:objects s m g - place)
 (:init (at s) (road s m) (road m g) (road s g) (= (len s m) 2) (= (len m g) 3) (= (len s g) 7) (= (total-cost) 0))
 (:goal (at g)) (:metric minimize (total-cost)))
