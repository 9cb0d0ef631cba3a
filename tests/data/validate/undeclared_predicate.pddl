; A blocksworld problem whose goal uses a predicate the domain does not declare.
(define (problem blocks-3-typo)
  (:domain blocksworld)
  (:objects a b c)
  (:init (on c a) (on-table a) (on-table b) (clear c) (clear b) (arm-empty))
  (:goal (and (on a b) (ontop b c))))
