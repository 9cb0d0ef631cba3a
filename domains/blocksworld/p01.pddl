; Three blocks: c on a; a and b on the table. Goal: the tower a-b-c.
(define (problem blocks-3)
  (:domain blocksworld)
  (:objects a b c)
  (:init (on c a) (on-table a) (on-table b) (clear c) (clear b) (arm-empty))
  (:goal (and (on a b) (on b c))))
