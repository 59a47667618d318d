# (Named LandingStatus, not LandingState: deckland::LandingState is the library's enum.)
# State of deckland's landing state machine (the seven states of the paper, lower case).
Header header
string state                     # initialization, inspection, holding, descending, ascending,
                                 # compensation, landing (or a mission task outside landing);
                                 # with MAVROS also waiting (not yet in OFFBOARD and armed) and
                                 # paused (the pilot took over): the mission does not run
string reason                    # why the last transition happened
float64 since_s                  # seconds in this state
uint32 aborts                    # landing attempts aborted so far
bool gave_up                     # true when the abort limit was reached (holding at safe altitude)
