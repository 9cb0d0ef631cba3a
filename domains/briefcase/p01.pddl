; Deliver a document to the office and a book to the shop, then come home.
(define (problem briefcase-2)
  (:domain briefcase)
  (:objects office shop - location
            doc book - portable)
  (:init (at-b home) (at doc home) (at book home)
         (destination doc office) (destination book shop))
  (:goal (and (all-delivered) (at-b home))))
