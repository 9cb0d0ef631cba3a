; Blocks world with a single arm: four operators, untyped STRIPS.
(define (domain blocksworld)
  (:requirements :strips)
  (:predicates
    (on ?x ?y)        ; block ?x sits on block ?y
    (on-table ?x)     ; block ?x sits on the table
    (clear ?x)        ; nothing is on ?x
    (holding ?x)      ; the arm holds ?x
    (arm-empty))      ; the arm holds nothing

  (:action pickup
    :parameters (?x)
    :precondition (and (clear ?x) (on-table ?x) (arm-empty))
    :effect (and (holding ?x)
                 (not (clear ?x)) (not (on-table ?x)) (not (arm-empty))))

  (:action putdown
    :parameters (?x)
    :precondition (holding ?x)
    :effect (and (on-table ?x) (clear ?x) (arm-empty)
                 (not (holding ?x))))

  (:action stack
    :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (arm-empty)
                 (not (holding ?x)) (not (clear ?y))))

  (:action unstack
    :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (arm-empty))
    :effect (and (holding ?x) (clear ?y)
                 (not (on ?x ?y)) (not (clear ?x)) (not (arm-empty)))))
