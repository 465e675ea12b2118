# localiser_reconfigure.test: settings unlike cfg/Localiser.cfg's defaults (decimation 1,
# threads 2, lost_after 1 s), to see that these survive the server's start.
detector:
  decimation: 2.0
  threads: 1
lost_after: 2.0
