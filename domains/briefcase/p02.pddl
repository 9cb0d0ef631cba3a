; An umbrella with no destination rides along in the briefcase; the keys are already
; where they belong.
(define (problem briefcase-3)
  (:domain briefcase)
  (:objects office shop - location
            doc umbrella keys - portable)
  (:init (at-b home) (at doc home) (at umbrella home) (in umbrella) (at keys shop)
         (destination doc shop) (destination keys shop))
  (:goal (and (all-delivered) (at umbrella shop) (at-b shop))))
