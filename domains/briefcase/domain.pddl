; A briefcase carries whatever is in it (forall + when); an object is delivered when it
; is out of the briefcase at its destination, a derived predicate; all objects with a
; destination delivered is another, over the first (forall, imply, exists, negation).
(define (domain briefcase)
  (:requirements :adl :derived-predicates)
  (:types location portable)
  (:constants home - location)
  (:predicates
    (at-b ?l - location)
    (at ?o - portable ?l - location)
    (in ?o - portable)
    (destination ?o - portable ?l - location)
    (delivered ?o - portable)
    (all-delivered))

  (:derived (delivered ?o - portable)
    (and (not (in ?o))
         (exists (?l - location) (and (at ?o ?l) (destination ?o ?l)))))

  (:derived (all-delivered)
    (forall (?o - portable)
      (imply (exists (?l - location) (destination ?o ?l))
             (delivered ?o))))

  (:action move
    :parameters (?from ?to - location)
    :precondition (and (at-b ?from) (not (= ?from ?to)))
    :effect (and (at-b ?to) (not (at-b ?from))
                 (forall (?o - portable)
                   (when (in ?o)
                     (and (at ?o ?to) (not (at ?o ?from)))))))

  (:action put-in
    :parameters (?o - portable ?l - location)
    :precondition (and (at ?o ?l) (at-b ?l) (not (in ?o)))
    :effect (in ?o))

  (:action take-out
    :parameters (?o - portable)
    :precondition (in ?o)
    :effect (not (in ?o))))
