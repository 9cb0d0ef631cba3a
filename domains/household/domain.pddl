;; roblm household domain: the ALFRED household world.
;;
;; Same types, predicates and action semantics as ALFRED's extended task domain, so
;; problems written for that domain load against this one. Differences, all additive:
;; the type names used in preconditions are declared as constants, parameters of
;; `distance` are typed, `:typing` is declared, and two preconditions that every
;; reachable state satisfies are stated (an object in a receptacle is reached from that
;; receptacle's location: `receptacleAtLocation` in the two actions that read
;; `inReceptacle` next to `objectAtLocation`). They change no plan; they keep the
;; grounding from pairing every receptacle with every location.
;;
;; The invariant holds in every problem this crate writes (an object placed in a
;; receptacle gets the receptacle's location) and every action keeps it.
;;
;; Locations are interaction poses on a 0.25 m grid; `(distance ?from ?to)` is the number
;; of grid steps on the shortest path between them, and `totalCost` sums the action costs.

(define (domain put_task)
  (:requirements :adl :typing)
  (:types agent location receptacle object rtype otype)
  (:constants
    SinkBasinType MicrowaveType FridgeType - rtype
    KnifeType ButterKnifeType - otype)

  (:predicates
    (atLocation ?a - agent ?l - location)                   ; the agent is at the location
    (receptacleAtLocation ?r - receptacle ?l - location)    ; the receptacle is reached from the location (static)
    (objectAtLocation ?o - object ?l - location)            ; the object is reached from the location
    (openable ?r - receptacle)                              ; the receptacle can be opened (static)
    (opened ?r - receptacle)                                ; the receptacle is open
    (inReceptacle ?o - object ?r - receptacle)              ; the object is in or on the receptacle
    (isReceptacleObject ?o - object)                        ; the object can hold other objects (static)
    (inReceptacleObject ?innerObject - object ?outerObject - object) ; one object is in another
    (wasInReceptacle ?o - object ?r - receptacle)           ; the object is or was in the receptacle
    (receptacleType ?r - receptacle ?t - rtype)             ; the receptacle's type (static)
    (objectType ?o - object ?t - otype)                     ; the object's type (static)
    (holds ?a - agent ?o - object)                          ; the agent holds the object
    (holdsAny ?a - agent)                                   ; the agent holds some object
    (holdsAnyReceptacleObject ?a - agent)                   ; the agent holds a receptacle object
    (isClean ?o - object)                                   ; the object was cleaned in a sink
    (cleanable ?o - object)                                 ; the object can be cleaned (static)
    (isHot ?o - object)                                     ; the object was heated
    (heatable ?o - object)                                  ; the object can be heated (static)
    (isCool ?o - object)                                    ; the object was cooled
    (coolable ?o - object)                                  ; the object can be cooled (static)
    (toggleable ?o - object)                                ; the object can be switched on and off (static)
    (isOn ?o - object)                                      ; the object is switched on
    (isToggled ?o - object)                                 ; the object was toggled
    (sliceable ?o - object)                                 ; the object can be sliced (static)
    (isSliced ?o - object))                                 ; the object is sliced

  (:functions
    (distance ?from - location ?to - location) - number
    (totalCost) - number)

  ;; Move between two locations; every receptacle must be closed.
  (:action GotoLocation
    :parameters (?a - agent ?lStart - location ?lEnd - location)
    :precondition (and (atLocation ?a ?lStart)
                       (forall (?re - receptacle) (not (opened ?re))))
    :effect (and (atLocation ?a ?lEnd)
                 (not (atLocation ?a ?lStart))
                 (increase (totalCost) (distance ?lStart ?lEnd))))

  ;; Open a receptacle at the agent's location while no other is open.
  (:action OpenObject
    :parameters (?a - agent ?l - location ?r - receptacle)
    :precondition (and (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l)
                       (openable ?r)
                       (forall (?re - receptacle) (not (opened ?re))))
    :effect (and (opened ?r)
                 (increase (totalCost) 1)))

  ;; Close an open receptacle at the agent's location.
  (:action CloseObject
    :parameters (?a - agent ?al - location ?r - receptacle)
    :precondition (and (atLocation ?a ?al)
                       (receptacleAtLocation ?r ?al)
                       (openable ?r)
                       (opened ?r))
    :effect (and (not (opened ?r))
                 (increase (totalCost) 1)))

  ;; Pick up an object that is in a receptacle.
  (:action PickupObjectInReceptacle1
    :parameters (?a - agent ?l - location ?o - object ?r - receptacle)
    :precondition (and (atLocation ?a ?l)
                       (objectAtLocation ?o ?l)
                       (inReceptacle ?o ?r)
                       (receptacleAtLocation ?r ?l)
                       (not (holdsAny ?a)))
    :effect (and (forall (?re - receptacle) (not (inReceptacle ?o ?re)))
                 (not (objectAtLocation ?o ?l))
                 (holds ?a ?o)
                 (holdsAny ?a)
                 (increase (totalCost) 1)))

  ;; Pick up an object that is in no receptacle.
  (:action PickupObjectNoReceptacle
    :parameters (?a - agent ?l - location ?o - object)
    :precondition (and (atLocation ?a ?l)
                       (objectAtLocation ?o ?l)
                       (forall (?r - receptacle) (not (inReceptacle ?o ?r)))
                       (not (holdsAny ?a)))
    :effect (and (not (objectAtLocation ?o ?l))
                 (holds ?a ?o)
                 (holdsAny ?a)
                 (increase (totalCost) 1)))

  ;; Put the held object into a receptacle at the agent's location.
  (:action PutObjectInReceptacle1
    :parameters (?a - agent ?l - location ?ot - otype ?o - object ?r - receptacle)
    :precondition (and (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l)
                       (objectType ?o ?ot)
                       (holds ?a ?o)
                       (not (holdsAnyReceptacleObject ?a)))
    :effect (and (inReceptacle ?o ?r)
                 (not (holds ?a ?o))
                 (not (holdsAny ?a))
                 (increase (totalCost) 1)
                 (objectAtLocation ?o ?l)))

  ;; Put the held object into a receptacle object (a bowl, a plate) at the agent's location.
  (:action PutObjectInReceptacleObject1
    :parameters (?a - agent ?l - location ?ot - otype ?o - object ?outerO - object ?outerR - receptacle)
    :precondition (and (atLocation ?a ?l)
                       (objectAtLocation ?outerO ?l)
                       (isReceptacleObject ?outerO)
                       (not (isReceptacleObject ?o))
                       (objectType ?o ?ot)
                       (holds ?a ?o)
                       (not (holdsAnyReceptacleObject ?a))
                       (inReceptacle ?outerO ?outerR)
                       (receptacleAtLocation ?outerR ?l))
    :effect (and (inReceptacleObject ?o ?outerO)
                 (inReceptacle ?o ?outerR)
                 (not (holds ?a ?o))
                 (not (holdsAny ?a))
                 (increase (totalCost) 1)
                 (objectAtLocation ?o ?l)))

  ;; Put a held receptacle object, with what it holds, into a receptacle.
  (:action PutReceptacleObjectInReceptacle1
    :parameters (?a - agent ?l - location ?ot - otype ?outerO - object ?r - receptacle)
    :precondition (and (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l)
                       (objectType ?outerO ?ot)
                       (holds ?a ?outerO)
                       (holdsAnyReceptacleObject ?a)
                       (isReceptacleObject ?outerO))
    :effect (and (forall (?obj - object)
                   (when (holds ?a ?obj)
                     (and (not (holds ?a ?obj))
                          (objectAtLocation ?obj ?l)
                          (inReceptacle ?obj ?r))))
                 (not (holdsAny ?a))
                 (not (holdsAnyReceptacleObject ?a))
                 (increase (totalCost) 1)))

  ;; Clean the held object in a sink basin at the agent's location.
  (:action CleanObject
    :parameters (?a - agent ?l - location ?r - receptacle ?o - object)
    :precondition (and (receptacleType ?r SinkBasinType)
                       (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l)
                       (holds ?a ?o))
    :effect (and (increase (totalCost) 5)
                 (isClean ?o)))

  ;; Heat the held object in a microwave at the agent's location.
  (:action HeatObject
    :parameters (?a - agent ?l - location ?r - receptacle ?o - object)
    :precondition (and (or (receptacleType ?r MicrowaveType))
                       (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l)
                       (holds ?a ?o))
    :effect (and (increase (totalCost) 5)
                 (isHot ?o)))

  ;; Cool the held object in a fridge at the agent's location.
  (:action CoolObject
    :parameters (?a - agent ?l - location ?r - receptacle ?o - object)
    :precondition (and (or (receptacleType ?r FridgeType))
                       (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l)
                       (holds ?a ?o))
    :effect (and (increase (totalCost) 5)
                 (isCool ?o)))

  ;; Switch a toggleable object at the agent's location on or off.
  (:action ToggleObject
    :parameters (?a - agent ?l - location ?o - object)
    :precondition (and (atLocation ?a ?l)
                       (objectAtLocation ?o ?l)
                       (toggleable ?o))
    :effect (and (increase (totalCost) 5)
                 (when (isOn ?o) (not (isOn ?o)))
                 (when (not (isOn ?o)) (isOn ?o))
                 (isToggled ?o)))

  ;; Slice an object at the agent's location with a held knife.
  (:action SliceObject
    :parameters (?a - agent ?l - location ?co - object ?ko - object)
    :precondition (and (or (objectType ?ko KnifeType)
                           (objectType ?ko ButterKnifeType))
                       (atLocation ?a ?l)
                       (objectAtLocation ?co ?l)
                       (sliceable ?co)
                       (holds ?a ?ko))
    :effect (and (increase (totalCost) 5)
                 (isSliced ?co))))
