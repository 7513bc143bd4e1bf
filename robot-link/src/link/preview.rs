//! The previews for RViz-style viewers: the original and proposed tool paths (`nav_msgs/Path`)
//! and the planned trajectory (`moveit_msgs/DisplayTrajectory`), latched; and the wait before a
//! goal goes out until every viewer that is there has them.
//!
//! The writers are DDS writers of the link's own participant (not ros2-client publishers), so
//! the link can ask whether every matched reader has acknowledged them: a viewer that discovered
//! the writers late gets the latched previews only then, possibly after a goal sent on topics
//! matched earlier.

use std::cell::Cell;
use std::time::{Duration, Instant};

use ros2_client::{MessageTypeName, Node};
use rustdds::no_key::DataWriterCdr;
use rustdds::{DomainParticipant, Timestamp, Topic, TopicDescription};

use super::Preview;
use super::discovery::Discovery;
use crate::config::{DISPLAY_TRAJECTORY_TOPIC, ORIGINAL_PATH_TOPIC, RESHAPED_PATH_TOPIC, RosConfig};
use crate::error::LinkError;
use crate::kinematics::PandaKinematics;
use crate::messages;
use crate::ros;

/// How long after the link is set up the first goal waits for preview readers (RViz, a cell's
/// monitor) that discovery has not matched yet.
const DISCOVERY_GRACE: Duration = Duration::from_secs(2);
/// How long the first goal waits for them at least (a link that took long to find its
/// controller may not have heard of a viewer on the same participant yet).
const FIRST_GOAL_GRACE: Duration = Duration::from_millis(500);
/// How long newly matched readers are given to be taken in by the writers.
const MATCH_SETTLE: Duration = Duration::from_millis(50);
/// How long a goal waits for the matched preview readers to acknowledge the latest previews.
const ACKNOWLEDGE_WAIT: Duration = Duration::from_secs(1);
/// How often the matches are looked at during [`DISCOVERY_GRACE`].
const MATCH_POLL: Duration = Duration::from_millis(20);

/// The three latched preview writers.
pub(super) struct PreviewWriters {
    original_path: DataWriterCdr<messages::Path>,
    reshaped_path: DataWriterCdr<messages::Path>,
    planned_path: DataWriterCdr<messages::DisplayTrajectory>,
    /// The model name the plan is shown for (the joint prefix without its underscore).
    model: String,
    /// The joints of the plan, in the configured order.
    joint_names: Vec<String>,
    /// When the writers were created.
    created: Instant,
    /// Whether a goal has waited for the previews yet (only the first waits for discovery).
    waited_once: Cell<bool>,
}

impl PreviewWriters {
    /// Creates the writers on `participant`, on the topics in the configured namespace.
    pub(super) fn create(node: &Node, participant: &DomainParticipant, config: &RosConfig) -> Result<Self, LinkError> {
        let dds = |error: rustdds::dds::CreateError| LinkError::Dds(format!("{error:?}"));
        let qos = ros::preview_qos();
        let publisher = participant.create_publisher(&(&qos).into()).map_err(dds)?;
        let topic = |relative: &str, kind: MessageTypeName| -> Result<Topic, LinkError> {
            node.create_topic(&ros::name(&config.namespace, relative)?, kind, &qos)
                .map_err(|error| LinkError::Dds(format!("{error:?}")))
        };
        let original = topic(ORIGINAL_PATH_TOPIC, ros::path_type())?;
        let reshaped = topic(RESHAPED_PATH_TOPIC, ros::path_type())?;
        let planned = topic(DISPLAY_TRAJECTORY_TOPIC, ros::display_trajectory_type())?;
        Ok(Self {
            original_path: publisher.create_datawriter_no_key_cdr(&original, None).map_err(dds)?,
            reshaped_path: publisher.create_datawriter_no_key_cdr(&reshaped, None).map_err(dds)?,
            planned_path: publisher.create_datawriter_no_key_cdr(&planned, None).map_err(dds)?,
            model: config.joint_prefix.trim_end_matches('_').to_string(),
            joint_names: config.joint_names(),
            created: Instant::now(),
            waited_once: Cell::new(false),
        })
    }

    /// Publishes both paths, then the plan (when there is one).
    pub(super) fn publish(&self, preview: Preview) {
        let orientation = PandaKinematics::gripper_down();
        for (writer, path) in [(&self.original_path, preview.original), (&self.reshaped_path, preview.reshaped)] {
            if let Err(error) = writer.write(ros::path_message(&path, &orientation), Some(Timestamp::now())) {
                tracing::warn!("path preview not published: {error:?}");
            }
        }
        let display =
            preview.plan.and_then(|plan| ros::display_trajectory_message(&plan, &self.joint_names, &self.model));
        if let Some(message) = display
            && let Err(error) = self.planned_path.write(message, Some(Timestamp::now()))
        {
            tracing::warn!("planned trajectory preview not published: {error:?}");
        }
    }

    /// Waits until the previews published so far have reached every viewer. The first goal
    /// first waits until every writer has a matched reader, at most until [`DISCOVERY_GRACE`]
    /// after set-up or [`FIRST_GOAL_GRACE`] from now, whichever is later; every goal then waits
    /// until every matched reader acknowledged the previews (at most [`ACKNOWLEDGE_WAIT`]).
    pub(super) async fn delivered(&self, discovery: &Discovery) {
        if !self.waited_once.replace(true) && !self.all_matched(discovery) {
            let deadline = (self.created + DISCOVERY_GRACE).max(Instant::now() + FIRST_GOAL_GRACE);
            while !self.all_matched(discovery) && Instant::now() < deadline {
                tokio::time::sleep(MATCH_POLL).await;
            }
            tokio::time::sleep(MATCH_SETTLE).await;
        }
        let acknowledged = async {
            let (original, reshaped, planned) = tokio::join!(
                self.original_path.async_wait_for_acknowledgments(),
                self.reshaped_path.async_wait_for_acknowledgments(),
                self.planned_path.async_wait_for_acknowledgments(),
            );
            [original, reshaped, planned].into_iter().all(|acked| matches!(acked, Ok(true)))
        };
        match tokio::time::timeout(ACKNOWLEDGE_WAIT, acknowledged).await {
            Ok(true) => {}
            Ok(false) => tracing::warn!("a preview viewer did not acknowledge the previews"),
            Err(_) => tracing::warn!("a preview viewer did not acknowledge the previews within {ACKNOWLEDGE_WAIT:?}"),
        }
    }

    /// Whether discovery knows a reader on each preview topic.
    fn all_matched(&self, discovery: &Discovery) -> bool {
        let topics = [self.original_path.topic(), self.reshaped_path.topic(), self.planned_path.topic()];
        discovery.has_readers_on(&topics.map(|topic| topic.name()))
    }
}
