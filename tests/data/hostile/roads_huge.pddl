;; s->m costs 1, m->g 1e20; s->g (100) has no road.
(define (problem roads-huge) (:domain roads) (:objects s m g - place)
 (:init (at s) (road s m) (road m g) (= (len s m) 1) (= (len m g) 100000000000000000000) (= (len s g) 100) (= (total-cost) 0))
 (:goal (at g)) (:metric minimize (total-cost)))
