; A pallet scanned, wrapped at the wrapping station and shipped; a crate moved out of
; the wrapping station's way first is not needed, the gripper is.
(define (problem warehouse-p03)
  (:domain warehouse)
  (:objects shelf1 - shelf dock1 dock2 - dock scan1 wrap1 - station
            pallet1 - pallet crate1 - crate)
  (:init
    (robot-at dock2) (holding crate1)
    (at pallet1 shelf1)
    (scanner scan1) (wrapper wrap1)
    (road dock2 shelf1) (road shelf1 scan1) (road scan1 wrap1) (road wrap1 dock1)
    (road dock1 dock2) (road dock2 dock1) (road wrap1 shelf1)
    (= (road-length dock2 shelf1) 5) (= (road-length shelf1 scan1) 2)
    (= (road-length scan1 wrap1) 1) (= (road-length wrap1 dock1) 4)
    (= (road-length dock1 dock2) 1) (= (road-length dock2 dock1) 1)
    (= (road-length wrap1 shelf1) 3)
    (= (total-cost) 0))
  (:goal (and (wrapped pallet1) (at pallet1 dock1) (at crate1 dock2)))
  (:metric minimize (total-cost)))
