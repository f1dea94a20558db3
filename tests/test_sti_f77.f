C     A Fortran 77 host for librotyre_sti.so. It calls the STI tyre subroutine TYR501 the
C     way an MBS solver written in Fortran does: every argument by reference, CHARACTER*256
C     strings (gfortran passes their lengths after the last argument), a road EXTERNAL
C     that the plugin does not call; then a second tyre on the host's own road routine
C     (FLATRD, ISWTCH 201). Coarse test tyre (interface tests, not converged),
C     fixed axle 0.300 m, 5 m/s, driven rim, over the 4 mm x 200 mm bevelled cleat.
C     The forces must equal those of the native C API for the same case (STIREF in
C     test_sti_f77_ref.c) to 1e-6 relative.
C     Arguments: the .tir and the .rdf path (GET_COMMAND_ARGUMENT, the one Fortran 2003
C     intrinsic used: Fortran 77 has no command line).
      PROGRAM STIF77
      IMPLICIT NONE
      INTEGER NSTEP
      PARAMETER (NSTEP = 20)
      INTEGER NDEV, ISWTCH, JOBFLG, IDTYRE, NDEQVR, NTYPAR, NCHTDS,
     &        IDROAD, NROPAR, NCHRDS, NVARS, NWORK, NIWORK, IERR
      INTEGER IWRKAR(1)
      DOUBLE PRECISION TIME, DIS(3), TRAMAT(3,3), ANGTWC, VEL(3),
     &        OMEGA(3), OMEGAR
      DOUBLE PRECISION DEQVAR(1), TYPARR(20), ROPAR(1), FORCES(3),
     &        TORQUE(3), DEQINI(1), DEQDER(1), VARINF(100), WRKARR(1)
      CHARACTER*256 CHTDST, CHRDST, TYRMOD
      DOUBLE PRECISION FSTI(6, 0:NSTEP), FNAT(6, 0:NSTEP)
      DOUBLE PRECISION H, V, X0, RE, DT, DF, DM, SF, SM, FZ0
      INTEGER I, J, K, LENTRM, NFAIL, NCHRD2
      CHARACTER*256 RDNAME
      INTEGER NRCALL, NRBAD, NRINIT, NRFIN
      COMMON /RDCNT/ NRCALL, NRBAD, NRINIT, NRFIN
      EXTERNAL DUMRD, FLATRD, LENTRM
      PARAMETER (H = 0.300D0, V = 5.0D0, X0 = 0.88D0, RE = 0.311D0)
      PARAMETER (DT = 1.0D-3)

      NFAIL = 0
      CALL GET_COMMAND_ARGUMENT(1, CHTDST)
      CALL GET_COMMAND_ARGUMENT(2, CHRDST)
      NCHTDS = LENTRM(CHTDST)
      NCHRDS = LENTRM(CHRDST)
      NDEV = 6
      ISWTCH = 1
      IDTYRE = 3
      IDROAD = 0
      NROPAR = 1
      DO 10 J = 1, 3
         DO 9 I = 1, 3
            TRAMAT(I, J) = 0.0D0
    9    CONTINUE
   10 CONTINUE
      DO 11 I = 1, 3
         TRAMAT(I, I) = 1.0D0
         DIS(I) = 0.0D0
         VEL(I) = 0.0D0
         OMEGA(I) = 0.0D0
   11 CONTINUE
      TIME = 0.0D0
      ANGTWC = 0.0D0
      OMEGAR = 0.0D0

C     sizing
      NDEQVR = -1
      NTYPAR = -1
      NVARS = -1
      NWORK = -1
      NIWORK = -1
      JOBFLG = 1
      CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, DUMRD, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST,
     &     FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS, VARINF,
     &     NWORK, WRKARR, NIWORK, IWRKAR, IERR)
      WRITE(*, '(A, 5I5)') ' sizing: NDEQVR NTYPAR NVARS NWORK NIWORK',
     &     NDEQVR, NTYPAR, NVARS, NWORK, NIWORK
      IF (IERR .NE. 0 .OR. NDEQVR .NE. 0 .OR. NTYPAR .NE. 20 .OR.
     &    NVARS .NE. 100 .OR. NWORK .LT. 1 .OR. NIWORK .LT. 1) THEN
         WRITE(*, *) 'FAIL: sizing'
         NFAIL = NFAIL + 1
      END IF

C     init: read the .tir and the road
      JOBFLG = 2
      CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, DUMRD, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST,
     &     FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS, VARINF,
     &     NWORK, WRKARR, NIWORK, IWRKAR, IERR)
      WRITE(*, '(A, I2, 2A)') ' init: IERR ', IERR, ' TYRMOD ',
     &     TYRMOD(1:LENTRM(TYRMOD))
      IF (IERR .NE. 0 .OR. TYRMOD(256:256) .NE. ' ' .OR.
     &    TYPARR(7) .LT. 0.3D0 .OR. TYPARR(7) .GT. 0.33D0) THEN
         WRITE(*, *) 'FAIL: init', TYPARR(7)
         STOP 1
      END IF

C     normal calls, differencing, step accepted
      DO 30 I = 0, NSTEP
         TIME = I * DT
         DIS(1) = X0 + V * TIME
         DIS(3) = H
         VEL(1) = V
         OMEGAR = V / RE
         ANGTWC = OMEGAR * TIME
         JOBFLG = 0
         CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, DUMRD, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST,
     &     FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS, VARINF,
     &     NWORK, WRKARR, NIWORK, IWRKAR, IERR)
         IF (IERR .NE. 0) THEN
            WRITE(*, *) 'FAIL: step ', I, ' ', TYRMOD(1:LENTRM(TYRMOD))
            STOP 1
         END IF
         DO 20 K = 1, 3
            FSTI(K, I) = FORCES(K)
            FSTI(K + 3, I) = TORQUE(K)
   20    CONTINUE
C        differencing: the axle 1 micrometre higher
         JOBFLG = 5
         DIS(3) = H + 1.0D-6
         CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, DUMRD, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST,
     &     FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS, VARINF,
     &     NWORK, WRKARR, NIWORK, IWRKAR, IERR)
         IF (IERR .NE. 0 .OR. FORCES(3) .GE. FSTI(3, I)) THEN
            WRITE(*, *) 'FAIL: differencing at step ', I, FORCES(3)
            NFAIL = NFAIL + 1
         END IF
         DIS(3) = H
         JOBFLG = 4
         CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, DUMRD, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST,
     &     FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS, VARINF,
     &     NWORK, WRKARR, NIWORK, IWRKAR, IERR)
         IF (IERR .NE. 0) THEN
            WRITE(*, *) 'FAIL: accept at step ', I
            NFAIL = NFAIL + 1
         END IF
   30 CONTINUE

C     end
      JOBFLG = 99
      CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, DUMRD, IDROAD, NROPAR, ROPAR, NCHRDS, CHRDST,
     &     FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS, VARINF,
     &     NWORK, WRKARR, NIWORK, IWRKAR, IERR)
      IF (IERR .NE. 0) NFAIL = NFAIL + 1

C     the native C API, same case
      CALL STIREF(CHTDST, CHRDST, NSTEP, DT, H, V, X0, RE, FNAT, IERR)
      IF (IERR .NE. 0) THEN
         WRITE(*, *) 'FAIL: native reference run'
         STOP 1
      END IF
      DF = 0.0D0
      DM = 0.0D0
      SF = 1.0D-300
      SM = 1.0D-300
      DO 40 I = 0, NSTEP
         DO 39 K = 1, 3
            DF = MAX(DF, ABS(FSTI(K, I) - FNAT(K, I)))
            DM = MAX(DM, ABS(FSTI(K + 3, I) - FNAT(K + 3, I)))
            SF = MAX(SF, ABS(FNAT(K, I)))
            SM = MAX(SM, ABS(FNAT(K + 3, I)))
   39    CONTINUE
   40 CONTINUE
      FZ0 = FSTI(3, 0)
      WRITE(*, '(A, F8.1, A, F8.1, A)') ' Fz at the start ', FZ0,
     &     ' N, at the end ', FSTI(3, NSTEP), ' N'
      WRITE(*, '(A, 1P, 2E10.3)')
     &     ' max relative difference to the native run (F, M)',
     &     DF / SF, DM / SM
      IF (DF / SF .GT. 1.0D-6 .OR. DM / SM .GT. 1.0D-6) THEN
         WRITE(*, *) 'FAIL: forces differ from the native run'
         NFAIL = NFAIL + 1
      END IF
      IF (FZ0 .LT. 1000.0D0) THEN
         WRITE(*, *) 'FAIL: no load at the start'
         NFAIL = NFAIL + 1
      END IF

C     the host's own road: tyre 4, ISWTCH 201 (hundreds digit 2), a flat
C     road routine (FLATRD). At the start pose the cleat is 0.12 m ahead,
C     so the forces must be those of tyre 3 at step 0.
      ISWTCH = 201
      IDTYRE = 4
      RDNAME = 'FLAT-HOST'
      NCHRD2 = LENTRM(RDNAME)
      NRCALL = 0
      NRBAD = 0
      NRINIT = 0
      NRFIN = 0
      TIME = 0.0D0
      DIS(1) = X0
      DIS(3) = H
      VEL(1) = V
      OMEGAR = V / RE
      ANGTWC = 0.0D0
      DO 50 J = 2, 3
         IF (J .EQ. 2) JOBFLG = 2
         IF (J .EQ. 3) JOBFLG = 0
         CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, FLATRD, IDROAD, NROPAR, ROPAR, NCHRD2,
     &     RDNAME, FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS,
     &     VARINF, NWORK, WRKARR, NIWORK, IWRKAR, IERR)
         IF (IERR .NE. 0) THEN
            WRITE(*, *) 'FAIL: host road, JOBFLG ', JOBFLG, ' ',
     &           TYRMOD(1:LENTRM(TYRMOD))
            STOP 1
         END IF
   50 CONTINUE
      DF = 0.0D0
      DO 51 K = 1, 3
         DF = MAX(DF, ABS(FORCES(K) - FSTI(K, 0)),
     &            ABS(TORQUE(K) - FSTI(K + 3, 0)))
   51 CONTINUE
      JOBFLG = 99
      CALL TYR501(NDEV, ISWTCH, JOBFLG, IDTYRE, TIME, DIS, TRAMAT,
     &     ANGTWC, VEL, OMEGA, OMEGAR, NDEQVR, DEQVAR, NTYPAR, TYPARR,
     &     NCHTDS, CHTDST, FLATRD, IDROAD, NROPAR, ROPAR, NCHRD2,
     &     RDNAME, FORCES, TORQUE, DEQINI, DEQDER, TYRMOD, NVARS,
     &     VARINF, NWORK, WRKARR, NIWORK, IWRKAR, IERR)
      WRITE(*, '(A, I9, A, 3I3, A, 1P, E10.3, A)')
     &     ' host road: ', NRCALL, ' calls (init, final, bad:',
     &     NRINIT, NRFIN, NRBAD, '), |F - F(file road)| ', DF, ' N'
      IF (NRCALL .LT. 1000 .OR. NRBAD .NE. 0 .OR. NRINIT .NE. 1 .OR.
     &    NRFIN .NE. 1 .OR. DF .GT. 1.0D-9 * SF) THEN
         WRITE(*, *) 'FAIL: host road routine'
         NFAIL = NFAIL + 1
      END IF
      IF (NFAIL .GT. 0) STOP 1
      WRITE(*, *) 'ok'
      END

C     The road routine a host passes; with ISWTCH 1 rotyre reads its road
C     from CHRDST and never calls it.
      SUBROUTINE DUMRD
      END

C     A host's TYDEX road routine: flat, z = 0, gradients given. Checks
C     the arguments rotyre passes (tyre id, CHRDST and its hidden length).
      SUBROUTINE FLATRD(TIME, DIS, IFLAG, JFLAG, IDTYRE, IDROAD, NROPAR,
     &     ROPAR, NCHRDS, CHRDST, NPRSUR, NROAD, Z, DZ, DDZ, DFLAG,
     &     PRSURF, IERR)
      IMPLICIT NONE
      INTEGER IFLAG, JFLAG, IDTYRE, IDROAD, NROPAR, NCHRDS, NPRSUR,
     &        NROAD, DFLAG, IERR
      DOUBLE PRECISION TIME, DIS(2), ROPAR(*), Z, DZ(2), DDZ(3),
     &        PRSURF(*)
      CHARACTER*(*) CHRDST
      INTEGER NRCALL, NRBAD, NRINIT, NRFIN
      COMMON /RDCNT/ NRCALL, NRBAD, NRINIT, NRFIN
      NRCALL = NRCALL + 1
      IF (JFLAG .EQ. 1) NRINIT = NRINIT + 1
      IF (JFLAG .EQ. 99) NRFIN = NRFIN + 1
      IF (IDTYRE .NE. 4 .OR. NCHRDS .NE. 9 .OR. LEN(CHRDST) .NE. 256
     &    .OR. CHRDST(1:9) .NE. 'FLAT-HOST' .OR. NPRSUR .LT. 1 .OR.
     &    TIME .NE. TIME .OR. DIS(1) .NE. DIS(1)) NRBAD = NRBAD + 1
      NROAD = 1
      Z = 0.0D0
      DZ(1) = 0.0D0
      DZ(2) = 0.0D0
      DDZ(1) = 0.0D0
      DDZ(2) = 0.0D0
      DDZ(3) = 0.0D0
      DFLAG = 2
      IERR = 0
      END

C     Length without trailing blanks.
      INTEGER FUNCTION LENTRM(S)
      CHARACTER*(*) S
      INTEGER I
      DO 10 I = LEN(S), 1, -1
         IF (S(I:I) .NE. ' ') THEN
            LENTRM = I
            RETURN
         END IF
   10 CONTINUE
      LENTRM = 0
      END
