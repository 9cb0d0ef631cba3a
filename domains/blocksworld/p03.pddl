; Five blocks in two towers (b on a, e on d on c); goal: one tower a-b-c-d-e, e at the bottom.
(define (problem blocks-5)
  (:domain blocksworld)
  (:objects a b c d e)
  (:init (on-table a) (on b a) (on-table c) (on d c) (on e d)
         (clear b) (clear e) (arm-empty))
  (:goal (and (on a b) (on b c) (on c d) (on d e) (on-table e))))
