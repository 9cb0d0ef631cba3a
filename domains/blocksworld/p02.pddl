; Four blocks: reverse the tower d-c-b-a (d on top).
(define (problem blocks-4)
  (:domain blocksworld)
  (:objects a b c d)
  (:init (on-table a) (on b a) (on c b) (on d c) (clear d) (arm-empty))
  (:goal (and (on a b) (on b c) (on c d))))
