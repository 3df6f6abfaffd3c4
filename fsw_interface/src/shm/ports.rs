//! Typed publisher, subscriber and notifier wrappers that turn iceoryx2 errors
//! into [`TransportError`]s naming the service.

use super::services::ShmService;
use super::services::{EVENT_MESSAGE, Event, PubSub};
use crate::transport::TransportError;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::port::update_connections::UpdateConnections;
use iceoryx2::prelude::{PortFactory, ZeroCopySend};
use std::fmt::Debug;

/// Sending end of one publish-subscribe service.
pub struct Sender<T: Debug + ZeroCopySend + 'static> {
    service: PubSub<T>,
    publisher: Publisher<ShmService, T, ()>,
}

impl<T: Debug + ZeroCopySend + Copy + 'static> Sender<T> {
    /// A publisher on `service`.
    pub fn new(service: PubSub<T>) -> Result<Self, TransportError> {
        let publisher = service
            .publisher_builder()
            .create()
            .map_err(|e| open_port_error(service.name().as_str(), "publisher", e))?;
        Ok(Self { service, publisher })
    }

    /// Publishes a copy of `value` (never blocks: full subscriber queues drop their oldest).
    pub fn send(&self, value: &T) -> Result<(), TransportError> {
        self.publisher
            .send_copy(*value)
            .map(|_| ())
            .map_err(|e| TransportError::Send {
                service: self.service.name().to_string(),
                message: format!("{e:?}"),
            })
    }

    /// Connects subscribers that joined since the last send (delivers history to them).
    pub fn update_connections(&self) -> Result<(), TransportError> {
        self.publisher
            .update_connections()
            .map_err(|e| TransportError::Send {
                service: self.service.name().to_string(),
                message: format!("cannot connect new subscribers: {e:?}"),
            })
    }

    /// Subscribers currently registered on the service.
    pub fn subscriber_count(&self) -> usize {
        self.service.dynamic_config().number_of_subscribers()
    }
}

/// Receiving end of one publish-subscribe service.
pub struct Receiver<T: Debug + ZeroCopySend + 'static> {
    service: PubSub<T>,
    subscriber: Subscriber<ShmService, T, ()>,
}

impl<T: Debug + ZeroCopySend + Copy + 'static> Receiver<T> {
    /// A subscriber on `service` (with the service's full history request).
    pub fn new(service: PubSub<T>) -> Result<Self, TransportError> {
        let subscriber = service
            .subscriber_builder()
            .create()
            .map_err(|e| open_port_error(service.name().as_str(), "subscriber", e))?;
        Ok(Self {
            service,
            subscriber,
        })
    }

    /// The oldest unread sample, without waiting.
    pub fn try_receive(&self) -> Result<Option<T>, TransportError> {
        match self.subscriber.receive() {
            Ok(sample) => Ok(sample.map(|s| *s.payload())),
            Err(e) => Err(TransportError::Receive {
                service: self.service.name().to_string(),
                message: format!("{e:?}"),
            }),
        }
    }

    /// Reads the queue to its end and returns the newest sample, if any.
    pub fn drain_newest(&self) -> Result<Option<T>, TransportError> {
        let mut newest = None;
        while let Some(value) = self.try_receive()? {
            newest = Some(value);
        }
        Ok(newest)
    }

    /// The service, for its node list.
    pub fn service(&self) -> &PubSub<T> {
        &self.service
    }
}

/// Wake-up notifier of the peer's event service.
pub struct Waker {
    service_name: String,
    notifier: Notifier<ShmService>,
}

impl Waker {
    /// A notifier on `service`.
    pub fn new(service: &Event) -> Result<Self, TransportError> {
        let service_name = service.name().to_string();
        let notifier = service
            .notifier_builder()
            .default_event_id(EVENT_MESSAGE)
            .create()
            .map_err(|e| open_port_error(&service_name, "notifier", e))?;
        Ok(Self {
            service_name,
            notifier,
        })
    }

    /// Wakes the peer (a no-op syscall-wise while an earlier wake-up is unread).
    pub fn wake(&self) -> Result<(), TransportError> {
        self.notifier
            .notify()
            .map(|_| ())
            .map_err(|e| TransportError::Send {
                service: self.service_name.clone(),
                message: format!("cannot wake the peer: {e:?}"),
            })
    }
}

/// A [`TransportError::Open`] for a port of `service`.
pub fn open_port_error(service: &str, port: &str, error: impl Debug) -> TransportError {
    TransportError::Open {
        service: service.to_string(),
        message: format!("cannot create {port}: {error:?}"),
    }
}
