; A robot in the way: r1 must walk round r2, which must stay at c10, to reach c20.
; A 5 x 4 field: cell cXY is column X (0-4), row Y (0-3).
(define (problem blocked)
  (:domain soccer-grid)
  (:objects c00 c10 c20 c30 c40 c01 c11 c21 c31 c41 c02 c12 c22 c32 c42 c03 c13 c23 c33 c43 - cell
            r1 r2 - robot
            b1 - ball)
  (:init
         (adjacent c00 c10) (adjacent c00 c01) (adjacent c10 c20) (adjacent c10 c00)
         (adjacent c10 c11) (adjacent c20 c30) (adjacent c20 c10) (adjacent c20 c21)
         (adjacent c30 c40) (adjacent c30 c20) (adjacent c30 c31) (adjacent c40 c30)
         (adjacent c40 c41) (adjacent c01 c11) (adjacent c01 c02) (adjacent c01 c00)
         (adjacent c11 c21) (adjacent c11 c01) (adjacent c11 c12) (adjacent c11 c10)
         (adjacent c21 c31) (adjacent c21 c11) (adjacent c21 c22) (adjacent c21 c20)
         (adjacent c31 c41) (adjacent c31 c21) (adjacent c31 c32) (adjacent c31 c30)
         (adjacent c41 c31) (adjacent c41 c42) (adjacent c41 c40) (adjacent c02 c12)
         (adjacent c02 c03) (adjacent c02 c01) (adjacent c12 c22) (adjacent c12 c02)
         (adjacent c12 c13) (adjacent c12 c11) (adjacent c22 c32) (adjacent c22 c12)
         (adjacent c22 c23) (adjacent c22 c21) (adjacent c32 c42) (adjacent c32 c22)
         (adjacent c32 c33) (adjacent c32 c31) (adjacent c42 c32) (adjacent c42 c43)
         (adjacent c42 c41) (adjacent c03 c13) (adjacent c03 c02) (adjacent c13 c23)
         (adjacent c13 c03) (adjacent c13 c12) (adjacent c23 c33) (adjacent c23 c13)
         (adjacent c23 c22) (adjacent c33 c43) (adjacent c33 c23) (adjacent c33 c32)
         (adjacent c43 c33) (adjacent c43 c42)
         (at r1 c00) (occupied c00) (at r2 c10) (occupied c10)
         (hands-free r1) (hands-free r2) (ball-at b1 c42))
  (:goal (and (at r1 c20) (at r2 c10))))
