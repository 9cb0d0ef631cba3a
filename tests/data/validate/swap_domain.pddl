; Registers that swap their values with conditional effects. The result is right only
; when every `when` reads the state before the step and deletes go before adds.
(define (domain registers)
  (:requirements :typing :conditional-effects)
  (:types register value)
  (:predicates (holds ?r - register ?v - value))
  (:action swap
    :parameters (?a ?b - register)
    :effect (forall (?v - value)
              (and (when (holds ?a ?v) (and (holds ?b ?v) (not (holds ?a ?v))))
                   (when (holds ?b ?v) (and (holds ?a ?v) (not (holds ?b ?v))))))))
