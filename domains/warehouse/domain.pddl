; A warehouse robot: one mobile base with one gripper. It drives along one-way road
; segments of given lengths between docks, shelves and stations, picks up and puts
; down loads (crates and pallets), scans a held load at a scanner and wraps a scanned
; load set down at a wrapping station. Driving costs the road's length, handling 1,
; wrapping 2.
(define (domain warehouse)
  (:requirements :strips :typing :action-costs)
  (:types place load - object
          dock shelf station - place
          crate pallet - load)
  (:predicates
    (robot-at ?p - place)
    (road ?from ?to - place)
    (at ?l - load ?p - place)
    (holding ?l - load)
    (gripper-free)
    (scanner ?p - station)
    (wrapper ?p - station)
    (scanned ?l - load)
    (wrapped ?l - load))
  (:functions
    (road-length ?from ?to - place) - number
    (total-cost) - number)

  (:action drive
    :parameters (?from ?to - place)
    :precondition (and (robot-at ?from) (road ?from ?to))
    :effect (and (not (robot-at ?from)) (robot-at ?to)
                 (increase (total-cost) (road-length ?from ?to))))

  (:action pick-up
    :parameters (?l - load ?p - place)
    :precondition (and (robot-at ?p) (at ?l ?p) (gripper-free))
    :effect (and (not (at ?l ?p)) (not (gripper-free)) (holding ?l)
                 (increase (total-cost) 1)))

  (:action put-down
    :parameters (?l - load ?p - place)
    :precondition (and (robot-at ?p) (holding ?l))
    :effect (and (at ?l ?p) (gripper-free) (not (holding ?l))
                 (increase (total-cost) 1)))

  (:action scan
    :parameters (?l - load ?s - station)
    :precondition (and (robot-at ?s) (scanner ?s) (holding ?l))
    :effect (and (scanned ?l) (increase (total-cost) 1)))

  (:action wrap
    :parameters (?l - load ?s - station)
    :precondition (and (robot-at ?s) (wrapper ?s) (at ?l ?s) (scanned ?l) (gripper-free))
    :effect (and (wrapped ?l) (increase (total-cost) 2))))
