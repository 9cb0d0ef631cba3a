; A switch that can only be turned off: the goal (on) is unreachable.
(define (domain switch)
  (:requirements :strips :negative-preconditions)
  (:predicates (on) (broken))
  (:action turn-off
    :parameters ()
    :precondition (on)
    :effect (and (not (on)) (broken))))
