//! The console's one internal event queue: actions from keys, services and tasks to the app.

use tokio::sync::mpsc;

use super::action::Action;

/// The sending end of the action queue; cheap to clone, usable from any thread or task.
#[derive(Debug, Clone)]
pub struct ActionSender(mpsc::UnboundedSender<Action>);

impl ActionSender {
    /// Queues an action for the app. Returns false when the console has already closed.
    pub fn send(&self, action: Action) -> bool {
        self.0.send(action).is_ok()
    }
}

/// The console's one internal event queue.
pub struct ActionQueue {
    sender: ActionSender,
    receiver: mpsc::UnboundedReceiver<Action>,
}

impl ActionQueue {
    /// An empty queue.
    pub fn new() -> ActionQueue {
        let (sender, receiver) = mpsc::unbounded_channel();
        ActionQueue { sender: ActionSender(sender), receiver }
    }

    /// A sender for services, tasks and tests.
    pub fn sender(&self) -> ActionSender {
        self.sender.clone()
    }

    /// Waits for the next action.
    pub async fn next(&mut self) -> Option<Action> {
        self.receiver.recv().await
    }

    /// The next action if one is waiting, without waiting.
    pub fn try_next(&mut self) -> Option<Action> {
        self.receiver.try_recv().ok()
    }
}

impl Default for ActionQueue {
    fn default() -> Self {
        ActionQueue::new()
    }
}
