; A domain using every construct the front end models.
(DEFINE (DOMAIN Features)
  (:REQUIREMENTS :adl :derived-predicates :action-costs) ; flags in upper case
  (:types room box - object
          crate - box ; subtype
          robot)
  (:constants Hall - room Lid - (either box crate))
  (:predicates (at ?r - robot ?l - room) (in ?b - box ?l - room)
               (open ?b - box) (reachable ?a ?b - room) (connected ?a ?b - room) (Marked ?b))
  (:functions (total-cost) - number
              (distance ?from ?to))
  (:derived (reachable ?a ?b - room)
     (or (connected ?a ?b)
         (exists (?c - room) (and (connected ?a ?c) (reachable ?c ?b)))))
  (:action Move
    :parameters (?r - robot ?from ?to - room)
    :precondition (and (at ?r ?from) (reachable ?from ?to) (not (= ?from ?to))
                       (imply (at ?r Hall) (forall (?b - box) (not (open ?b)))))
    :effect (and (not (at ?r ?from)) (at ?r ?to)
                 (forall (?b - box) (when (in ?b ?from) (Marked ?b)))
                 (increase (total-cost) (distance ?from ?to))))
  (:action wait
    :parameters ()
    :precondition ()
    :effect (and (increase (total-cost) (+ 1 (* 2 (- 0.5))))
                 (decrease (total-cost) 1.25))))
