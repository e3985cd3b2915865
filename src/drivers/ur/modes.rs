//! The controller's modes as RTDE numbers them and the dashboard names them.

/// `robot_mode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RobotMode {
    /// -1.
    NoController,
    /// 0.
    Disconnected,
    /// 1.
    ConfirmSafety,
    /// 2.
    Booting,
    /// 3.
    PowerOff,
    /// 4.
    PowerOn,
    /// 5: powered, brakes engaged.
    Idle,
    /// 6.
    Backdrive,
    /// 7: brakes released, ready to move.
    Running,
}

/// `safety_mode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SafetyMode {
    /// 1.
    Normal,
    /// 2.
    Reduced,
    /// 3.
    ProtectiveStop,
    /// 4.
    Recovery,
    /// 5.
    SafeguardStop,
    /// 6.
    SystemEmergencyStop,
    /// 7.
    RobotEmergencyStop,
    /// 8.
    Violation,
    /// 9.
    Fault,
}

/// `runtime_state`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RuntimeState {
    /// 0.
    Stopping,
    /// 1.
    Stopped,
    /// 2.
    Playing,
    /// 3.
    Pausing,
    /// 4.
    Paused,
    /// 5.
    Resuming,
}

macro_rules! coded {
    ($ty:ident, $code:ty, $( $variant:ident = $num:literal, $name:literal; )*) => {
        impl $ty {
            /// Every value.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),*];

            /// The RTDE number.
            pub fn code(self) -> $code {
                match self { $($ty::$variant => $num),* }
            }

            /// The value of an RTDE number.
            pub fn from_code(code: $code) -> Option<Self> {
                match code { $($num => Some($ty::$variant),)* _ => None }
            }

            /// The dashboard's name.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),* }
            }

            /// The value of a dashboard name.
            pub fn from_name(name: &str) -> Option<Self> {
                match name { $($name => Some($ty::$variant),)* _ => None }
            }
        }
    };
}

coded!(RobotMode, i32,
    NoController = -1, "NO_CONTROLLER";
    Disconnected = 0, "DISCONNECTED";
    ConfirmSafety = 1, "CONFIRM_SAFETY";
    Booting = 2, "BOOTING";
    PowerOff = 3, "POWER_OFF";
    PowerOn = 4, "POWER_ON";
    Idle = 5, "IDLE";
    Backdrive = 6, "BACKDRIVE";
    Running = 7, "RUNNING";
);

coded!(SafetyMode, i32,
    Normal = 1, "NORMAL";
    Reduced = 2, "REDUCED";
    ProtectiveStop = 3, "PROTECTIVE_STOP";
    Recovery = 4, "RECOVERY";
    SafeguardStop = 5, "SAFEGUARD_STOP";
    SystemEmergencyStop = 6, "SYSTEM_EMERGENCY_STOP";
    RobotEmergencyStop = 7, "ROBOT_EMERGENCY_STOP";
    Violation = 8, "VIOLATION";
    Fault = 9, "FAULT";
);

coded!(RuntimeState, u32,
    Stopping = 0, "STOPPING";
    Stopped = 1, "STOPPED";
    Playing = 2, "PLAYING";
    Pausing = 3, "PAUSING";
    Paused = 4, "PAUSED";
    Resuming = 5, "RESUMING";
);

impl SafetyMode {
    /// True for either emergency stop.
    pub fn is_emergency_stop(self) -> bool {
        matches!(
            self,
            SafetyMode::SystemEmergencyStop | SafetyMode::RobotEmergencyStop
        )
    }

    /// True when the arm may move (normal or reduced).
    pub fn allows_motion(self) -> bool {
        matches!(self, SafetyMode::Normal | SafetyMode::Reduced)
    }
}
