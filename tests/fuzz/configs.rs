//! Every YAML configuration parser besides the catalogue's and the cameras'.

use std::path::Path;

use gazegrammar::perception::calibration::UserProfile;
use gazegrammar::perception::grasp_classifier::GraspCalibration;
use gazegrammar::perception::observer::ObserverConfig;
use gazegrammar::session::Setup;

/// Every configuration parser on `text`; none may panic.
pub fn check(text: &str) {
    let _ = ObserverConfig::from_yaml(text, Path::new("observer.yaml")).map_err(|e| e.to_string());
    let _ = UserProfile::parse(text, "profile.yaml").map_err(|e| e.to_string());
    let _ = GraspCalibration::from_yaml("grasp-calibration.yaml", text).map_err(|e| e.to_string());
    let _ = Setup::from_yaml(text).map_err(|e| e.to_string());
    #[cfg(feature = "ros2")]
    {
        use gazegrammar::ros2::config::NodeConfig;
        let path = Path::new("config/ros2.yaml");
        let _ = NodeConfig::from_yaml(text, path).map_err(|e| e.to_string());
    }
}
