//! The program's words in English, each a [`Word`]: the table a protocol's `text` translates,
//! by each word's name. A word is a value, so a misspelt or missing one fails to build; the key
//! list's own words are beside their bindings (`tui::keys::list`).

/// Declares the words: each a variant, its name in a protocol's `text` table, and its English.
macro_rules! words {
    ($($variant:ident $name:literal => $english:expr,)*) => {
        /// A word the program shows a participant.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Word {
            $(
                #[doc = $english]
                $variant,
            )*
        }

        impl Word {
            /// Every word, in the order of the screens.
            pub const ALL: &'static [Word] = &[$(Word::$variant,)*];

            /// Its name in a protocol's `text` table.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Word::$variant => $name,)*
                }
            }

            /// Its English.
            pub const fn english(self) -> &'static str {
                match self {
                    $(Word::$variant => $english,)*
                }
            }
        }
    };
}

words! {
    // The ID screen.
    IdTitle "id.title" => "rewardlab — teaching a robot by rewards",
    IdPrompt "id.prompt" => "Please type your participant ID and press Enter.",
    IdField "id.field" => "ID: {id}_",
    // Refusals on the ID screen.
    RefusedBadId "refused.bad_id" => "participant ID {id} is not allowed: use 1 to 32 letters, digits, '-' or '_', not starting with '-' (no spaces, dots or slashes)",
    RefusedNotEnrolled "refused.not_enrolled" => "{id} is not one of this study's participant IDs: type the ID exactly as you were given it, or ask the experimenter",
    RefusedFinished "refused.finished" => "participant {id} has already finished; a finished session is never reopened or overwritten (use another ID for a new session)",
    RefusedDeclined "refused.declined" => "participant {id} declined to take part; that record keeps nothing else and is never reopened (a new sitting needs another ID)",
    RefusedInUse "refused.in_use" => "participant {id} is open in another rewardlab right now; close that one first (two at once would corrupt the record)",
    RefusedOther "refused.other" => "{cause}",
    RefusedTooLong "refused.too_long" => "An ID has at most {max} characters: delete what is too many (Backspace), then press Enter.",
    RefusedTakeOverDeclined "refused.take_over_declined" => "The session of {id} stays where it is open. Type another ID, or ask the experimenter.",
    // A window too small.
    TooSmall "too_small" => "This window is too small ({width}×{height}). Please make it at least {min_width}×{min_height}: the session waits here as it was, and no key does anything until then (Ctrl+C quits at once; your answers are saved).",
    // The header.
    HeaderStart "header.start" => " rewardlab",
    HeaderFinished "header.finished" => " rewardlab · finished",
    HeaderPhase "header.phase" => " {id} · {title} · part {part} of {parts}",
    HeaderMove "header.move" => " {id} · part {part} of {parts} · move {move} of {moves} · {after}",
    HeaderLastPart "header.last_part" => "the last part",
    HeaderOnePartAfter "header.one_part_after" => "1 part after this",
    HeaderPartsAfter "header.parts_after" => "{count} parts after this",
    // The workspace's titles.
    WorkspaceTitle "workspace.title" => " workspace ",
    WorkspaceExample "workspace.example" => " an example from this part ",
    WorkspaceRun "workspace.run" => " the robot's run ",
    // The welcome.
    WelcomeTitle "welcome.title" => "Welcome",
    WelcomeRewards "welcome.rewards" => "You will teach a robot arm a skill by rewarding its moves. In each situation you see where the robot's hand is (●) and the move it makes (the arrow). Use the slider at the bottom to say how good that move is, then press Enter.",
    WelcomeActions "welcome.actions" => "You will teach a robot arm a skill by showing it moves. In each situation you see where the robot's hand is (●). Set the arrow to the move the hand should make, with the arrow keys, then press Enter.",
    WelcomeParts "welcome.parts" => "There are {count} short parts. Your answers are saved as you go.",
    WelcomeBegin "welcome.begin" => "Press Enter to begin.",
    // A phase's instructions.
    InstructionsIdealBefore "instructions.ideal_before" => "In this part the ideal {ideal} is shown as {mark} while you answer: a worked example.",
    InstructionsIdealAfter "instructions.ideal_after" => "In this part, once you press Enter, the ideal {ideal} is shown as {mark}, with the difference in words.",
    InstructionsStart "instructions.start" => "Press Enter to start.",
    IdealReward "ideal.reward" => "reward",
    IdealMove "ideal.move" => "move",
    IdealRewardMark "ideal.reward_mark" => "a second bar ({fill}) under yours",
    IdealMoveMark "ideal.move_mark" => "a dashed arrow (╍▶) beside yours",
    // Answering.
    Grid "grid" => "Grid lines are 35 mm apart, their dots {dot} mm.",
    MoveLength "move_length" => "This move is {length} mm long.",
    MoveLengthMagnified "move_length.magnified" => "This move is {length} mm long (drawn {zoom} times larger in the small frame).",
    MoveLengthNoRoom "move_length.no_room" => "This move is {length} mm long (no room here to draw it larger).",
    LegendHand "legend.hand" => "where the hand is",
    LegendBox "legend.box" => "the biggest moves allowed",
    LegendPoint "legend.point" => "the target point",
    LegendLine "legend.line" => "the target line",
    ShowHeading "show.heading" => "Where should the hand move?",
    ShowArrow "show.arrow" => "the move you show",
    ShowWhat "show.what" => "Set the arrow to the move the robot should make from here, then press Enter.",
    ShowIdeal "show.ideal" => "the ideal move from here",
    RateHeading "rate.heading" => "How good is this move?",
    RateArrow "rate.arrow" => "the move it makes",
    RateWhat "rate.what" => "Set the reward with the slider ({best} is the best, {worst} the worst) and press Enter.",
    RateIdeal "rate.ideal" => " the ideal reward for this move",
    AfterEnter "after_enter" => "After Enter you see the ideal {ideal} as {mark}.",
    // Feedback.
    FeedbackMoveHeading "feedback.move_heading" => "Your move and the ideal one",
    FeedbackYouShowed "feedback.you_showed" => "━▶ you showed  ({x}, {y}) mm",
    FeedbackIdealMove "feedback.ideal_move" => "╍▶ ideal       ({x}, {y}) mm",
    FeedbackMoveOff "feedback.move_off" => "Your arrow ends {distance} mm from the ideal one.",
    FeedbackMoveNext "feedback.move_next" => "Press Enter for the next one, or Backspace to change this move.",
    FeedbackRewardHeading "feedback.reward_heading" => "Your reward and the ideal one",
    FeedbackYouGave "feedback.you_gave" => "{fill} you gave   ",
    FeedbackIdealReward "feedback.ideal_reward" => "{fill} ideal      ",
    FeedbackRewardNext "feedback.reward_next" => "Press Enter for the next one, or Backspace to change this reward.",
    VerdictSpotOn "verdict.spot_on" => "Spot on.",
    VerdictHigh "verdict.high" => "You were {amount} too high.",
    VerdictLow "verdict.low" => "You were {amount} too low.",
    // The answer's line.
    SliderReward "slider.reward" => "reward ",
    SliderIdeal "slider.ideal" => "ideal  ",
    SliderWorst "slider.worst" => "worst",
    SliderBest "slider.best" => "best",
    AnswerMove "answer.move" => "move    ({x}, {y}) mm   (the arrow ━▶)",
    AnswerIdeal "answer.ideal" => "ideal   ({x}, {y}) mm   (the dashed arrow ╍▶)",
    AnswerKeys "answer.keys" => "arrows ±1 mm, Shift+arrows ±10 mm, a click on the workspace sets it",
    // The robot's turn.
    LearntHeading "learnt.heading" => "The robot learnt from your rewards",
    LearntPath "learnt.path" => "the robot's path (○ start, ● now)",
    LearntIdealPath "learnt.ideal_path" => "the ideal path (◆ its end)",
    LearntIdealPathBeside "learnt.ideal_path_beside" => "the ideal path (◆ its end, next to ●)",
    LearntUnsettledClose "learnt.unsettled_close" => "Your rewards were close to the ideal ones (within {off} on average). Learning from a few rewards is sensitive to small differences, so the robot's path is partly chance: the learner's limit, not your mistake.",
    LearntUnsettled "learnt.unsettled" => "The robot's learning did not settle on one answer from these rewards: it kept changing its mind, so the path it took is partly chance. Rewards that agree with each other help it settle.",
    LearntUnsettledOnly "learnt.unsettled_only" => "The robot's learning did not settle on one answer from these rewards, so the path it took is partly chance.",
    LearntUndetermined "learnt.undetermined" => "The robot needs more varied examples before it can learn this well. That is not your doing: the next parts give it more.",
    LearntArmMoving "learnt.arm_moving" => "The robot arm is moving… (Space or Esc stops it)",
    LearntDrawing "learnt.drawing" => "The robot is moving… (Enter shows the whole path)",
    Continue "continue" => "Press Enter to continue.",
    AdviceHeading "advice.heading" => "Something to work on",
    AdviceReading "advice.reading" => "Your rewards in this part: {reading}.",
    // The readings of a participant's rewards (the diagnosis's, src/math/diagnose.rs).
    ReadingTowardRewarded "reading.toward_rewarded" => "rewards moving toward the target, which the robot's reward does not care about: only where the hand is and how big the move is count",
    ReadingTowardPunished "reading.toward_punished" => "punishes moving toward the target, which the robot's reward does not care about",
    ReadingBigMovesTooLittle "reading.big_moves_too_little" => "penalises big moves too little: a big move should cost as much as being far away",
    ReadingBigMovesTooMuch "reading.big_moves_too_much" => "penalises big moves too much",
    ReadingFarTooLittle "reading.far_too_little" => "penalises being far from the target too little",
    ReadingFarTooMuch "reading.far_too_much" => "penalises being far from the target too much: rewards are on too large a scale",
    ReadingShiftedUp "reading.shifted_up" => "rewards are shifted upward by about {amount}",
    ReadingShiftedDown "reading.shifted_down" => "rewards are shifted downward by about {amount}",
    ReadingInconsistent "reading.inconsistent" => "inconsistent: similar pairs got very different rewards (typically {spread} apart from the pattern)",
    ReadingUnfitted "reading.unfitted" => "this phase could not be fitted: its rewards give numbers out of range",
    ReadingUndetermined "reading.undetermined" => "this phase cannot tell the weights apart: its pairs differ too little",
    ReadingNoClearDeparture "reading.no_clear_departure" => "no clear departure from the ideal among what this phase can tell ({which})",
    ReadingClose "reading.close" => "rewards close to the ideal",
    AdviceExample "advice.example" => "For example, the move drawn here: you gave {given}; the ideal reward is {ideal}.",
    // What the robot did.
    RobotHaltedUnmoved "robot.halted_unmoved" => "The robot was stopped before it moved: the window became too small to watch it.",
    RobotStoppedUnmoved "robot.stopped_unmoved" => "You stopped the robot before it moved.",
    RobotFaultUnmoved "robot.fault_unmoved" => "The robot stopped with a fault before it moved.",
    RobotUnmoved "robot.unmoved" => "The robot did not move.",
    RobotTheLine "robot.the_line" => "the line",
    RobotTheTarget "robot.the_target" => "the target",
    RobotFault "robot.fault" => "The robot stopped with a fault after {steps} of {planned} steps, {to} mm from {target}.",
    RobotHalted "robot.halted" => "The robot was stopped after {steps} of {planned} steps, {to} mm from {target}: the window became too small to watch it.",
    RobotStopped "robot.stopped" => "You stopped the robot after {steps} of {planned} steps, {to} mm from {target}.",
    RobotSwingingAt "robot.swinging_at" => "The robot kept swinging back and forth, about {near} mm from {target}, and never settled.",
    RobotSwingingBetween "robot.swinging_between" => "The robot kept swinging back and forth, between {near} and {far} mm from {target}, and never settled.",
    RobotSlid "robot.slid" => "The robot reached the line and slid along it.",
    RobotReached "robot.reached" => "The robot reached {target}.",
    RobotAway "robot.away" => "The robot moved away from {target}: it started {from} mm from it and ended {to} mm away.",
    RobotClosest "robot.closest" => " At its closest it was {closest} mm away.",
    RobotCloser "robot.closer" => "The robot got closer to {target} but stopped short: from {from} mm to {to} mm.",
    RobotAsFar "robot.as_far" => "The robot ended about as far from {target} as it started, {to} mm.",
    RobotStillMoving "robot.still_moving" => " It was still moving at the end.",
    RobotWall "robot.wall" => " It hit {wall}.",
    RobotWallSide "robot.wall_side" => "the {side} wall",
    RobotWallsTwo "robot.walls_two" => "the {a} and {b} walls",
    RobotWallsThree "robot.walls_three" => "the {a}, {b} and {c} walls",
    RobotWallsAll "robot.walls_all" => "all four walls",
    RobotCircled "robot.circled" => "The robot went round {target} in circles, {times}, between {near} and {far} mm from it.",
    RobotCircledAt "robot.circled_at" => "The robot went round {target} in circles, {times}, about {far} mm from it.",
    RobotCircledLine "robot.circled_line" => "The robot went round in circles across the line, {times}, going up to {far} mm from it.",
    RobotOnce "robot.once" => "once",
    RobotTwice "robot.twice" => "twice",
    RobotTimes "robot.times" => "{n} times",
    RobotTop "robot.top" => "top",
    RobotBottom "robot.bottom" => "bottom",
    RobotLeft "robot.left" => "left",
    RobotRight "robot.right" => "right",
    // The end.
    DoneThanks "done.thanks" => "Thank you!",
    // The lines the terminal keeps after the program has left (after `rewardlab: `).
    ExitSaved "exit.saved" => "thank you; your answers are saved",
    ExitCode "exit.code" => "your completion code is {code}",
    ExitDeclined "exit.declined" => "thank you; you chose not to take part, and nothing you answered was kept",
    ExitNotSaved "exit.not_saved" => "not every answer could be saved; please tell the experimenter",
    DoneSaved "done.saved" => "You have finished every part. Your answers are saved.",
    DoneCode "done.code" => "Your completion code:",
    DoneLeave "done.leave" => "Press Enter or q to leave.",
    DeclinedThanks "declined.thanks" => "Thank you.",
    DeclinedNothingKept "declined.nothing_kept" => "You chose not to take part. Nothing you answered has been kept.",
    // The steps around the phases.
    StepMoreBelow "step.more_below" => " ↓ more below ",
    QuestionNumber "question.number" => "Question {number} of {count}",
    QuestionNumberOptional "question.number_optional" => "Question {number} of {count} (optional)",
    QuestionAnswer "question.answer" => "Your answer: {typed}_{unit}",
    QuestionRange "question.range" => "a number from {min} to {max}",
    QuestionRangeWhole "question.range_whole" => "a whole number from {min} to {max}",
    QuestionLength "question.length" => "{count} of at most {max} characters",
    ProblemUnanswered "problem.unanswered" => "Please answer this question to go on.",
    ProblemNotANumber "problem.not_a_number" => "Please type a number (digits, with . for a decimal).",
    ProblemOutOfRange "problem.out_of_range" => "Please give a number from {min} to {max}.",
    ProblemNotWhole "problem.not_whole" => "Please give a whole number.",
    ProblemTooManyDigits "problem.too_many_digits" => "A number of more than {max} digits cannot be kept as typed: please give at most {max}.",
    ProblemNotTypable "problem.not_typable" => "Only digits, a minus sign and a decimal point go into a number: that key was not taken.",
    ProblemTooLong "problem.too_long" => "This answer takes at most {max} characters: that key was not taken.",
    // Notices.
    NoticeNextNeedsAChoice "notice.next_needs_a_choice" => "This screen asks for a choice, which Next does not make: the key script must give it.",
    NoticePasted "notice.pasted" => "Pasted text is ignored: answer with the keys.",
    NoticeTooQuick "notice.too_quick" => "Enter came as the move appeared and was not taken: look, then press Enter.",
    NoticeFirstMove "notice.first_move" => "This is the first move of this part; there is none before it.",
    NoticeFirstQuestion "notice.first_question" => "This is the first question; there is none before it.",
    NoticeReadToEnd "notice.read_to_end" => "Please read the form to its end first (Down or PageDown), then press a to agree.",
    NoticeOnlyOptions "notice.only_options" => "There are only {count} options here.",
    NoticeBeginning "notice.beginning" => "This is the beginning of the text.",
    NoticeEndConsent "notice.end_consent" => "This is the end of the text: press a to agree, or d to decline.",
    NoticeEnd "notice.end" => "This is the end of the text: press Enter to continue.",
    // The questions over the screen.
    HelpTitle "help.title" => " help ",
    HelpKeys "help.keys" => "Keys",
    HelpClickSlider "help.click_slider" => "A mouse click on the slider also sets it.",
    HelpClickWorkspace "help.click_workspace" => "A mouse click on the workspace sets the arrowhead.",
    QuitTitle "quit.title" => "Quit now?",
    DeclineTitle "decline.title" => "Decline to take part?",
    DeclineWhat "decline.what" => "If you decline, the session ends now and keeps nothing but that you declined. This ID cannot be used again.",
    QuitSaved "quit.saved" => "Every answer you confirmed is saved; you can go on later with the same ID.",
    TakeOverTitle "take_over.title" => "The session of {id} is open elsewhere",
    TakeOverWhy "take_over.why" => "Perhaps a connection that dropped, or another window.",
    TakeOverWhat "take_over.what" => "Take it over? It saves every answer and closes there, and you go on here.",
    FaultTitle "fault.title" => "The robot stopped with a fault",
    FaultSaved "fault.saved" => "For the experimenter: every answer is saved.",
    SaveFailedFrame "save_failed.frame" => " saving failed ",
    SaveFailedTitle "save_failed.title" => "Your answers could not be saved",
    SaveFailedStop "save_failed.stop" => "Please stop here and call the experimenter. Nothing you answer now would be kept.",
    SaveFailedExperimenter "save_failed.experimenter" => "For the experimenter:",
    SaveFailedWhat "save_failed.what" => "Nothing after this failure was kept; the record on disk holds every answer confirmed before it. Fix the cause, then press Ctrl+C and start this participant again with the same ID to resume.",
    // The keys' names, as the help and the footer write them from the bindings (`tui::keys`).
    KeyUp "key.up" => "Up",
    KeyDown "key.down" => "Down",
    KeyLeft "key.left" => "Left",
    KeyRight "key.right" => "Right",
    KeyPageUp "key.page_up" => "PageUp",
    KeyPageUpShort "key.page_up.short" => "PgUp",
    KeyPageDown "key.page_down" => "PageDown",
    KeyPageDownShort "key.page_down.short" => "PgDn",
    KeyHome "key.home" => "Home",
    KeyEnd "key.end" => "End",
    KeyEnter "key.enter" => "Enter",
    KeyBackspace "key.backspace" => "Backspace",
    KeyEsc "key.esc" => "Esc",
    KeySpace "key.space" => "Space",
    KeyShift "key.shift" => "Shift+{key}",
    KeyCtrl "key.ctrl" => "Ctrl+{key}",
}
