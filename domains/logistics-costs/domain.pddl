; Logistics with action costs: trucks drive within a city, airplanes fly between
; airports. Driving costs the road length, flying twice the distance, loading and
; unloading 1. Typed, with a type hierarchy, `either`, equality and numeric fluents.
(define (domain logistics-costs)
  (:requirements :typing :equality :negative-preconditions :action-costs)
  (:types vehicle package location city - object
          truck airplane - vehicle
          airport - location)
  (:predicates
    (in-city ?l - location ?c - city)
    (at ?x - (either package vehicle) ?l - location)
    (in ?p - package ?v - vehicle))
  (:functions
    (road-length ?from ?to - location) - number
    (total-cost) - number)

  (:action load-truck
    :parameters (?p - package ?t - truck ?l - location)
    :precondition (and (at ?t ?l) (at ?p ?l))
    :effect (and (in ?p ?t) (not (at ?p ?l)) (increase (total-cost) 1)))

  (:action load-airplane
    :parameters (?p - package ?a - airplane ?l - airport)
    :precondition (and (at ?a ?l) (at ?p ?l))
    :effect (and (in ?p ?a) (not (at ?p ?l)) (increase (total-cost) 1)))

  (:action unload
    :parameters (?p - package ?v - vehicle ?l - location)
    :precondition (and (at ?v ?l) (in ?p ?v))
    :effect (and (at ?p ?l) (not (in ?p ?v)) (increase (total-cost) 1)))

  (:action drive
    :parameters (?t - truck ?from ?to - location ?c - city)
    :precondition (and (at ?t ?from) (in-city ?from ?c) (in-city ?to ?c)
                       (not (= ?from ?to)))
    :effect (and (at ?t ?to) (not (at ?t ?from))
                 (increase (total-cost) (road-length ?from ?to))))

  (:action fly
    :parameters (?a - airplane ?from ?to - airport)
    :precondition (and (at ?a ?from) (not (= ?from ?to)))
    :effect (and (at ?a ?to) (not (at ?a ?from))
                 (increase (total-cost) (* 2 (road-length ?from ?to))))))
