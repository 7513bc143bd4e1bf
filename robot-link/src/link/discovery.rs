//! What DDS discovery knows about the domain: which participants serve the action (and could
//! take a goal), which other actions are served, whether anyone answered at all. A participant
//! killed without a goodbye stays in discovery until its lease runs out, so these answers are
//! only ever combined with messages heard recently.

use std::collections::BTreeSet;
use std::time::Duration;

use rustdds::{DomainParticipant, RTPSEntity};

use super::phase::ControllerId;
use crate::config::{JOINT_STATES_TOPIC, RosConfig};
use crate::error::LinkError;

/// The services a goal needs; an action server has a request reader and a reply writer for each.
const SERVICES: [&str; 2] = ["send_goal", "get_result"];
/// How the DDS topic of an action's goal requests ends.
const GOAL_REQUEST_SUFFIX: &str = "/_action/send_goalRequest";
/// How many other served actions a diagnosis names.
const FOUND_LISTED: usize = 5;

/// One discovered remote endpoint: its participant and DDS topic.
type Endpoint = (ControllerId, String);

/// The domain as this link's participant discovered it.
pub(super) struct Discovery {
    participant: DomainParticipant,
    own: ControllerId,
    action: String,
    joint_states: String,
    domain: u16,
}

impl Discovery {
    pub(super) fn new(participant: DomainParticipant, config: &RosConfig) -> Self {
        let own = ControllerId::of(participant.guid());
        Self {
            participant,
            own,
            action: config.absolute_action_name(),
            joint_states: format!("{}{JOINT_STATES_TOPIC}", config.namespace_prefix()),
            domain: config.domain_id,
        }
    }

    /// The participants with every endpoint a goal needs: the request readers and reply writers
    /// of `send_goal` and `get_result`.
    pub(super) fn servers(&self) -> BTreeSet<ControllerId> {
        let (readers, writers) = (self.readers(), self.writers());
        let has = |endpoints: &[Endpoint], owner: ControllerId, topic: String| {
            endpoints.iter().any(|(who, name)| *who == owner && *name == topic)
        };
        readers
            .iter()
            .map(|(owner, _)| *owner)
            .filter(|owner| {
                SERVICES.iter().all(|service| {
                    has(&readers, *owner, format!("rq{}/_action/{service}Request", self.action))
                        && has(&writers, *owner, format!("rr{}/_action/{service}Reply", self.action))
                })
            })
            .collect()
    }

    /// Why no controller could be bound after `waited` (`live_servers` of the servers were
    /// heard from lately), from what discovery knows.
    pub(super) fn diagnose(&self, waited: Duration, live_servers: usize) -> LinkError {
        let (action, domain) = (self.action.clone(), self.domain);
        if live_servers > 1 {
            return LinkError::SeveralControllers { action, domain, count: live_servers };
        }
        if !self.servers().is_empty() {
            return LinkError::NoJointState { action, topic: self.joint_states.clone(), waited };
        }
        let readers = self.readers();
        if readers.is_empty() && self.writers().is_empty() {
            return LinkError::NothingOnDomain { domain, waited };
        }
        let found: BTreeSet<&str> = readers
            .iter()
            .filter_map(|(_, topic)| topic.strip_prefix("rq")?.strip_suffix(GOAL_REQUEST_SUFFIX))
            .collect();
        let found = found.into_iter().take(FOUND_LISTED).map(str::to_owned).collect();
        LinkError::NoController { action, domain, waited, found }
    }

    /// Whether another participant has a reader on each of the DDS `topics`.
    pub(super) fn has_readers_on(&self, topics: &[String]) -> bool {
        let readers = self.readers();
        topics.iter().all(|topic| readers.iter().any(|(_, name)| name == topic))
    }

    fn readers(&self) -> Vec<Endpoint> {
        self.participant
            .discovered_readers()
            .into_iter()
            .map(|reader| {
                let owner = ControllerId::of(reader.reader_proxy.remote_reader_guid);
                (owner, reader.subscription_topic_data.topic_name().clone())
            })
            .filter(|(owner, _)| *owner != self.own)
            .collect()
    }

    fn writers(&self) -> Vec<Endpoint> {
        self.participant
            .discovered_writers()
            .into_iter()
            .map(|writer| {
                let owner = ControllerId::of(writer.writer_proxy.remote_writer_guid);
                (owner, writer.publication_topic_data.topic_name)
            })
            .filter(|(owner, _)| *owner != self.own)
            .collect()
    }
}
