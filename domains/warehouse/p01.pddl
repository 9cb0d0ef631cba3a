; One crate from a shelf to the outbound dock.
(define (problem warehouse-p01)
  (:domain warehouse)
  (:objects shelf1 - shelf dock1 - dock crate1 - crate)
  (:init
    (robot-at dock1) (gripper-free)
    (at crate1 shelf1)
    (road dock1 shelf1) (road shelf1 dock1)
    (= (road-length dock1 shelf1) 4) (= (road-length shelf1 dock1) 4)
    (= (total-cost) 0))
  (:goal (at crate1 dock1))
  (:metric minimize (total-cost)))
