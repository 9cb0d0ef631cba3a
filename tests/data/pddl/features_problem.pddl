(define (problem features-1)
  (:domain features)
  (:metric minimize (total-cost)) ; before :objects, as ALFRED writes it
  (:objects r1 - robot kitchen bath - room b1 - crate)
  (:INIT (at r1 kitchen) (connected kitchen Hall) (connected hall bath) (in b1 kitchen)
         (not (open b1))
         (= (total-cost) 0) (= (distance kitchen hall) 2.5) (= (distance hall bath) 4))
  (:goal (and (at r1 bath) (Marked b1))))
